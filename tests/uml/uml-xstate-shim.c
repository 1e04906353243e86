/*
 * LD_PRELOAD shim for linux.uml: lets User-Mode Linux 6.1 run on hosts whose XSAVE area is larger
 * than the one it was built for.
 *
 * Why: UML saves and restores the FPU/vector state of its processes with
 * ptrace(PTRACE_{GET,SET}REGSET, NT_X86_XSTATE) using a fixed buffer of its build host's size
 * (2696 bytes: x87/SSE, AVX, AVX-512). Since Linux 5.14 the host kernel rejects a SETREGSET that is
 * not exactly its full user XSAVE size with EFAULT, and on CPUs with AMX that size is 11008 bytes.
 * UML then dies at its first process ("userspace - ptrace set fp regs failed, errno = 14", kernel
 * panic: attempted to kill init). GETREGSET with a short buffer still works (the kernel truncates).
 *
 * Fix: a short SETREGSET is widened to the host's size. The bytes UML knows are copied as they are;
 * the rest is zeroed and the components lying there are marked "in init state" in the XSAVE
 * header. That loses nothing: those components (AMX tile config and data) need a per-process
 * permission (arch_prctl ARCH_REQ_XCOMP_PERM) that UML never requests, so no UML process can have
 * live state in them. Every other ptrace request is passed through untouched.
 *
 * This is C, not C++, on purpose: it is loaded into a C program and must not pull in libstdc++ or
 * a sanitizer runtime. tests/uml/run-in-uml compiles it with the host's C compiler.
 */
#define _GNU_SOURCE
#include <cpuid.h>
#include <dlfcn.h>
#include <linux/elf.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <sys/ptrace.h>
#include <sys/types.h>
#include <sys/uio.h>

typedef long (*ptrace_fn)(enum __ptrace_request, ...);

enum { kMaxXstate = 64 * 1024, kBuffers = 4, kXstateBvOffset = 512 };

/* A few buffers handed out round-robin, so that a nested call (from a signal handler) cannot
 * overwrite one in use; static because UML calls ptrace on small kernel stacks. */
static _Alignas(64) unsigned char buffers[kBuffers][kMaxXstate];
static atomic_uint next_buffer;
static atomic_size_t host_size; /* the host's full NT_X86_XSTATE size; 0 = not known yet */

static ptrace_fn real_ptrace(void) {
  static ptrace_fn real;
  if (real == NULL) real = (ptrace_fn)dlsym(RTLD_NEXT, "ptrace");
  return real;
}

/* The host's full size, from a GETREGSET with a large buffer (the kernel shortens iov_len). */
static size_t full_size(pid_t pid, unsigned char *scratch) {
  size_t size = atomic_load(&host_size);
  if (size != 0) return size;
  struct iovec probe = {scratch, kMaxXstate};
  if (real_ptrace()(PTRACE_GETREGSET, pid, (void *)NT_X86_XSTATE, &probe) != 0) return 0;
  atomic_store(&host_size, probe.iov_len);
  return probe.iov_len;
}

/* Clears the XSTATE_BV bits of components that do not lie wholly within the first `known` bytes. */
static void clear_unknown_components(unsigned char *xsave, size_t known) {
  uint64_t bv;
  memcpy(&bv, xsave + kXstateBvOffset, sizeof bv);
  for (unsigned i = 2; i < 63; ++i) {
    if ((bv & (UINT64_C(1) << i)) == 0) continue;
    unsigned size, offset, ecx, edx;
    __cpuid_count(0xd, i, size, offset, ecx, edx);
    (void)ecx;
    (void)edx;
    if ((size_t)offset + size > known) bv &= ~(UINT64_C(1) << i);
  }
  memcpy(xsave + kXstateBvOffset, &bv, sizeof bv);
}

long ptrace(enum __ptrace_request request, ...) {
  va_list ap;
  va_start(ap, request);
  pid_t pid = va_arg(ap, pid_t);
  void *addr = va_arg(ap, void *);
  void *data = va_arg(ap, void *);
  va_end(ap);

  if (request == PTRACE_SETREGSET && (uintptr_t)addr == NT_X86_XSTATE && data != NULL) {
    const struct iovec *iov = data;
    unsigned char *buffer = buffers[atomic_fetch_add(&next_buffer, 1) % kBuffers];
    const size_t size = full_size(pid, buffer);
    if (iov->iov_len >= kXstateBvOffset + 8 && iov->iov_len < size && size <= kMaxXstate) {
      memset(buffer, 0, size);
      memcpy(buffer, iov->iov_base, iov->iov_len);
      clear_unknown_components(buffer, iov->iov_len);
      struct iovec widened = {buffer, size};
      return real_ptrace()(request, pid, addr, &widened);
    }
  }
  return real_ptrace()(request, pid, addr, data);
}
