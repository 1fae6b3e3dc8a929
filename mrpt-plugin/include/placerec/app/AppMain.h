/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/app/CommandLine.h>

#include <iostream>
#include <string>
#include <vector>

namespace placerec
{
/** The whole main() of an application class with initialize(args, out) and
 * run(out): usage errors exit 2, other errors 1, each printed with the
 * program's name. */
template <class App>
int appMain(const char* program, int argc, char** argv)
{
	App app;
	try
	{
		if (!app.initialize(std::vector<std::string>(argv + 1, argv + argc), std::cout)) return 0;
		return app.run(std::cout);
	}
	catch (const UsageError& e)
	{
		std::cerr << program << ": " << e.what() << "\n(see " << program << " --help)\n";
		return 2;
	}
	catch (const std::exception& e)
	{
		std::cerr << program << ": error: " << e.what() << "\n";
		return 1;
	}
}

}  // namespace placerec
