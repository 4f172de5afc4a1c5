#pragma once
// One headless GL context for a whole test program; tests skip when no
// headless GL exists here.
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "preview/HeadlessContext.h"

namespace skg::test {

inline HeadlessContext* glContext() {
  static std::unique_ptr<HeadlessContext> ctx = [] {
    try {
      return createHeadlessContext();
    } catch (const std::exception& e) {
      std::printf("no headless OpenGL: %s\n", e.what());
      return std::unique_ptr<HeadlessContext>();
    }
  }();
  return ctx.get();
}

}  // namespace skg::test

#define SKG_REQUIRE_GL()                                                              \
  if (!skg::test::glContext()) GTEST_SKIP() << "no headless OpenGL context here"; \
  skg::test::glContext()->makeCurrent()
