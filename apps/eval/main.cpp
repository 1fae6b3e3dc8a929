/* Multi-sensor place recognition (placerec). */
#include <placerec/app/AppMain.h>

#include "EvalApp.h"

int main(int argc, char** argv) { return placerec::appMain<placerec::EvalApp>("placerec-eval", argc, argv); }
