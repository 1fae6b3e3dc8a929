/* Multi-sensor place recognition (placerec). */
#include <placerec/app/AppMain.h>

#include "GraphSlamApp.h"

int main(int argc, char** argv)
{
	return placerec::appMain<placerec::GraphSlamApp>("placerec-graphslam", argc, argv);
}
