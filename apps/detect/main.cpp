/* Multi-sensor place recognition (placerec). */
#include <placerec/app/CommandLine.h>

#include <iostream>

#include "DetectApp.h"

int main(int argc, char** argv)
{
	placerec::DetectApp app;
	try
	{
		if (!app.initialize({argv + 1, argv + argc}, std::cout)) return 0;
		return app.run(std::cout);
	}
	catch (const placerec::UsageError& e)
	{
		std::cerr << "placerec-detect: " << e.what() << "\n(see placerec-detect --help)\n";
		return 2;
	}
	catch (const std::exception& e)
	{
		std::cerr << "placerec-detect: error: " << e.what() << "\n";
		return 1;
	}
}
