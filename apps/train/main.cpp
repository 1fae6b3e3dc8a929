/* Multi-sensor place recognition (placerec). */
#include <placerec/app/AppMain.h>

#include "TrainApp.h"

int main(int argc, char** argv) { return placerec::appMain<placerec::TrainApp>("placerec-train", argc, argv); }
