/* Multi-sensor place recognition (placerec). */
#include <placerec/app/AppMain.h>

#include "MatchApp.h"

int main(int argc, char** argv) { return placerec::appMain<placerec::MatchApp>("placerec-match", argc, argv); }
