/* Multi-sensor place recognition (placerec). */
#include <placerec/app/AppMain.h>

#include "TrialApp.h"

int main(int argc, char** argv) { return placerec::appMain<placerec::TrialApp>("placerec-trial", argc, argv); }
