#pragma once
// The Khronos glTF-Validator (npm package gltf-validator, installed in
// tools/npm by scripts/install-deps.sh) run on a written file through nodejs.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace skg::test {

struct ValidatorReport {
  int errors = -1, warnings = -1, infos = -1;
  std::string messages;  // one line each
};

// The validator's report, or nothing when nodejs or the package is absent
// (a failure to run otherwise is a test failure).
std::optional<ValidatorReport> validateGltf(const std::filesystem::path& file);

}  // namespace skg::test

// 0 errors and 0 warnings, or a skip with the reason when the validator is absent.
#define SKG_EXPECT_VALID_GLTF(file)                                                                   \
  do {                                                                                               \
    const auto validation = skg::test::validateGltf(file);                                                          \
    if (!validation) GTEST_SKIP() << "glTF-Validator not installed (scripts/install-deps.sh installs it)"; \
    EXPECT_EQ(validation->errors, 0) << validation->messages;                                               \
    EXPECT_EQ(validation->warnings, 0) << validation->messages;                                             \
    std::cout << (file).filename().string() << ": glTF-Validator " << validation->errors << " errors, "   \
              << validation->warnings << " warnings, " << validation->infos << " infos\n" << validation->messages;   \
  } while (0)
