# Sourced by tsan.sh, sanitize.sh and fuzz.sh.
# clang 14's sanitizers put their shadow memory at fixed addresses. On kernels
# with high-entropy ASLR (vm.mmap_rnd_bits above 28; 32 on recent kernels) a
# process's own mappings can land there and the sanitizer cannot start
# (ThreadSanitizer: "unexpected memory mapping"; AddressSanitizer: endless
# DEADLYSIGNAL). There the runs go without address randomisation: setarch -R,
# which needs no root and is inherited by every child process.
# SKINGRAPH_NO_ASLR=1 asks for it anywhere (to try it on a quiet kernel).
sanitizer_run=()
if [ "$(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo 0)" -gt 28 ] || [ "${SKINGRAPH_NO_ASLR:-0}" = 1 ]; then
  if setarch "$(uname -m)" -R true 2>/dev/null; then
    sanitizer_run=(setarch "$(uname -m)" -R)
    echo "sanitizers: running without address randomisation (vm.mmap_rnd_bits=$(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo '?'))"
  fi
fi
