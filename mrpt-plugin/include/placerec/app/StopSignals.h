/* Multi-sensor place recognition (placerec). */
#pragma once

namespace placerec
{
/** While alive, the first SIGINT (Ctrl-C) or SIGTERM asks the run to stop
 * instead of killing the process: requested() turns true, and the tool ends
 * its drive at the next record and writes its results for what it read. A
 * second signal kills the process as usual (the previous handlers are
 * restored by the first). One instance at a time. */
class StopSignals
{
   public:
	StopSignals();
	~StopSignals();
	StopSignals(const StopSignals&) = delete;
	StopSignals& operator=(const StopSignals&) = delete;

	/** Whether a stop has been asked for since construction. */
	static bool requested();
	/** The signal that asked (SIGINT or SIGTERM), 0 if none. */
	static int signal();
};

/** Exit status of a tool stopped by a signal, by the shell's convention
 * (128 + the signal's number: 130 for SIGINT, 143 for SIGTERM). */
int stoppedExitStatus(int signal);

}  // namespace placerec
