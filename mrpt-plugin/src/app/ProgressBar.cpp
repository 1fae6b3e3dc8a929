/* Multi-sensor place recognition (placerec). */
#include <placerec/app/ProgressBar.h>
#include <unistd.h>

#include <algorithm>

namespace placerec
{
ProgressBar::ProgressBar(std::string label, std::FILE* out)
	: m_label(std::move(label)), m_out(out), m_tty(::isatty(::fileno(out)) != 0)
{
}

ProgressBar::~ProgressBar()
{
	if (!m_finished && m_last_percent >= 0 && m_tty) std::fputc('\n', m_out);
}

void ProgressBar::update(double fraction, const std::string& detail)
{
	const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
	if (percent == m_last_percent) return;
	if (!m_tty && m_last_percent >= 0 && percent / 10 == m_last_percent / 10) return;
	m_last_percent = percent;
	constexpr int kWidth = 30;
	const int filled = percent * kWidth / 100;
	std::fprintf(
		m_out, "%s%s [%s%s] %3d%% %s%s", m_tty ? "\r" : "", m_label.c_str(),
		std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(),
		percent, detail.c_str(), m_tty ? "\x1b[K" : "\n");
	std::fflush(m_out);
}

void ProgressBar::finish(const std::string& detail)
{
	if (m_last_percent != 100 || !detail.empty())
	{
		m_last_percent = -1;
		update(1.0, detail);
	}
	if (m_tty) std::fputc('\n', m_out);
	m_finished = true;
}

}  // namespace placerec
