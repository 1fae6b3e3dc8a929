/* Multi-sensor place recognition (placerec). */
#include <placerec/app/StopSignals.h>

#include <csignal>
#include <stdexcept>

namespace placerec
{
namespace
{
volatile std::sig_atomic_t g_signal = 0;
bool g_installed = false;
struct sigaction g_previous_int, g_previous_term;

extern "C" void onStopSignal(int sig)
{
	g_signal = sig;
	// The next signal gets the process's usual handling.
	sigaction(SIGINT, &g_previous_int, nullptr);
	sigaction(SIGTERM, &g_previous_term, nullptr);
}
}  // namespace

StopSignals::StopSignals()
{
	if (g_installed) throw std::logic_error("StopSignals: one instance at a time");
	g_signal = 0;
	struct sigaction action = {};
	action.sa_handler = onStopSignal;
	// Reads the signal interrupts carry on: the stop is taken between records.
	action.sa_flags = SA_RESTART;
	sigemptyset(&action.sa_mask);
	sigaction(SIGINT, &action, &g_previous_int);
	sigaction(SIGTERM, &action, &g_previous_term);
	g_installed = true;
}

StopSignals::~StopSignals()
{
	sigaction(SIGINT, &g_previous_int, nullptr);
	sigaction(SIGTERM, &g_previous_term, nullptr);
	g_installed = false;
}

bool StopSignals::requested() { return g_signal != 0; }
int StopSignals::signal() { return int(g_signal); }

int stoppedExitStatus(int signal) { return 128 + signal; }

}  // namespace placerec
