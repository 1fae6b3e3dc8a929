/* Multi-sensor place recognition (placerec). */
#pragma once
// A machine with little memory, for fuzz targets whose readers call
// decoders that allocate what a corrupt input claims (LimitedMemory.cpp).

namespace placerec::fuzz
{
/** While one exists, memory that operator new hands out and is not given
 * back counts against one input's budget; past it, allocations fail. */
class InputMemoryBudget
{
   public:
	InputMemoryBudget();
	~InputMemoryBudget();
	InputMemoryBudget(const InputMemoryBudget&) = delete;
	InputMemoryBudget& operator=(const InputMemoryBudget&) = delete;
};

}  // namespace placerec::fuzz
