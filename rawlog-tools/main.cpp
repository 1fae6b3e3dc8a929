/* Multi-sensor place recognition (placerec). */
#include <iostream>

#include "RawlogTool.h"

int main(int argc, char** argv)
{
	return placerec::rawlog_tool::run(
		std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
}
