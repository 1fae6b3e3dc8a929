/* Multi-sensor place recognition (placerec). */
#include <placerec/app/AppMain.h>

#include "DetectApp.h"

int main(int argc, char** argv) { return placerec::appMain<placerec::DetectApp>("placerec-detect", argc, argv); }
