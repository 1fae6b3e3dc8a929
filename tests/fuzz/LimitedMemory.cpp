/* Multi-sensor place recognition (placerec). */
// MRPT's deserialisers allocate what a record claims before reading it: a
// rotating scan that claims 65535 x 65535 cells asks for 12 GB and zeroes
// it, a sensory frame that claims 30 million observations builds a deque
// of them in 500,000 small blocks. Under the fuzzer the first is reported
// as a finding before it can fail and the second as a hang; on a machine
// without the memory both fail. So this process models such a machine:
//
// - any one allocation over 32 MB fails: malloc returns null (ASan's
//   allocator is told so below; OpenCV's images check it and throw),
//   operator new and MRPT's aligned_malloc (its matrices) throw
//   std::bad_alloc. On a real machine MRPT's aligned_malloc returns null
//   unchecked when memory runs out and is then written through: MRPT's,
//   left alone (share/doc/hardening.md).
// - while an InputMemoryBudget exists, operator new fails once what it has
//   handed out since, and not had back, would pass 128 MB.
//
// No record of an input of the fuzzer's largest size (16 KB, up to 1,000
// times that inflated by gz) needs either. The reader must turn each
// failure into its "corrupt record" error.
#include "LimitedMemory.h"

#include <malloc.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace
{
constexpr size_t kLargestAllocation = size_t(32) << 20;
constexpr int64_t kInputBudget = int64_t(128) << 20;

std::atomic<int64_t> g_live_bytes{0};
std::atomic<int64_t> g_budget_base{0};
std::atomic<bool> g_budgeted{false};

void* allocate(size_t n) noexcept
{
	if (n > kLargestAllocation) return nullptr;
	if (g_budgeted.load(std::memory_order_relaxed) &&
		g_live_bytes.load(std::memory_order_relaxed) - g_budget_base.load(std::memory_order_relaxed) + int64_t(n) >
			kInputBudget)
		return nullptr;
	void* p = std::malloc(n ? n : 1);
	if (p) g_live_bytes.fetch_add(int64_t(malloc_usable_size(p)), std::memory_order_relaxed);
	return p;
}

void* allocateOrThrow(size_t n)
{
	if (void* p = allocate(n)) return p;
	throw std::bad_alloc();
}

void release(void* p) noexcept
{
	if (!p) return;
	g_live_bytes.fetch_sub(int64_t(malloc_usable_size(p)), std::memory_order_relaxed);
	std::free(p);
}
}  // namespace

namespace placerec::fuzz
{
InputMemoryBudget::InputMemoryBudget()
{
	g_budget_base = g_live_bytes.load();
	g_budgeted = true;
}
InputMemoryBudget::~InputMemoryBudget() { g_budgeted = false; }
}  // namespace placerec::fuzz

extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1:max_allocation_size_mb=32"; }

void* operator new(size_t n) { return allocateOrThrow(n); }
void* operator new[](size_t n) { return allocateOrThrow(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, size_t) noexcept { release(p); }
void operator delete[](void* p, size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }

namespace mrpt
{
// MRPT's own: aligned_alloc of the size rounded up to the alignment,
// released by mrpt::aligned_free (free, so not counted in the budget).
void* aligned_malloc(size_t size, size_t alignment)
{
	if (size > kLargestAllocation) throw std::bad_alloc();
	const size_t rounded = (size + alignment - 1) / alignment * alignment;
	if (void* p = std::aligned_alloc(alignment, rounded ? rounded : alignment)) return p;
	throw std::bad_alloc();
}
}  // namespace mrpt
