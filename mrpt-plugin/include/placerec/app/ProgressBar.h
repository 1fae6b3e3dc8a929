/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstdio>
#include <string>

namespace placerec
{
/** A terminal progress bar on stderr for long work. On a terminal it redraws
 * one line; otherwise (logs, CI) it prints a line every 10%. */
class ProgressBar
{
   public:
	explicit ProgressBar(std::string label, std::FILE* out = stderr);
	~ProgressBar();
	/** fraction in [0, 1]; `detail` is shown after the percentage. */
	void update(double fraction, const std::string& detail = "");
	void finish(const std::string& detail = "");

   private:
	std::string m_label;
	std::FILE* m_out;
	bool m_tty;
	int m_last_percent = -1;
	bool m_finished = false;
};

}  // namespace placerec
