// Uses the installed library: reads the KITTI test scan given as argument
// and prints its point count.
#include <placerec/io/KittiFiles.h>

#include <iostream>

int main(int argc, char** argv)
{
	if (argc != 2) return 2;
	std::cout << placerec::readKittiBin(argv[1]).size() << "\n";
	return 0;
}
