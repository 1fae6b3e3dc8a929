/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/config/CLoadableOptions.h>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>
#include <utility>

namespace placerec
{
/** A configuration problem: the message names the file, the section and the
 * key, and for an unknown key lists the valid ones. */
class OptionsError : public std::runtime_error
{
   public:
	using std::runtime_error::runtime_error;
};

/** Visitors over an options struct's field list. Every options struct
 * declares its fields once, in `visitFields(V&)`; loading, saving, key
 * validation and documentation all walk that one list, so load and save can
 * never drift apart and a save/load round trip is exact. */
class OptionsVisitor
{
   public:
	virtual ~OptionsVisitor() = default;
	virtual void real(
		const char* key, double& value, double min, double max,
		const char* doc) = 0;
	virtual void integer(
		const char* key, int& value, int min, int max, const char* doc) = 0;
	virtual void flag(const char* key, bool& value, const char* doc) = 0;
	virtual void text(const char* key, std::string& value, const char* doc) = 0;
	/** A string restricted to `allowed` values. */
	virtual void choice(
		const char* key, std::string& value,
		const std::vector<std::string>& allowed, const char* doc) = 0;
	/** An enumeration, spelled in the file by the given names. */
	template <class E>
	void enumeration(
		const char* key, E& value,
		std::initializer_list<std::pair<const char*, E>> names, const char* doc)
	{
		std::vector<std::string> spelled;
		std::string text;
		for (const auto& [name, e] : names)
		{
			spelled.emplace_back(name);
			if (e == value) text = name;
		}
		choice(key, text, spelled, doc);
		for (const auto& [name, e] : names)
			if (text == name) value = e;
	}
};

/** Runs the load, save and key-listing visitors (OptionsBase.cpp). */
namespace options_detail
{
std::string configSourceName(const mrpt::config::CConfigFileBase& c);
std::vector<std::string> keysInSection(
	const mrpt::config::CConfigFileBase& c, const std::string& section);
/** Throws OptionsError for keys of `section` not in `valid`. */
void rejectUnknownKeys(
	const mrpt::config::CConfigFileBase& c, const std::string& section,
	const std::vector<std::string>& valid);

class Loader : public OptionsVisitor
{
   public:
	Loader(const mrpt::config::CConfigFileBase& c, const std::string& section)
		: m_c(c), m_section(section)
	{
	}
	void real(const char*, double&, double, double, const char*) override;
	void integer(const char*, int&, int, int, const char*) override;
	void flag(const char*, bool&, const char*) override;
	void text(const char*, std::string&, const char*) override;
	void choice(
		const char*, std::string&, const std::vector<std::string>&,
		const char*) override;

   private:
	/** The raw text of `key`, or false when the key is absent. */
	bool raw(const char* key, std::string& out) const;
	[[noreturn]] void fail(const char* key, const std::string& what) const;
	const mrpt::config::CConfigFileBase& m_c;
	const std::string& m_section;
};

class Saver : public OptionsVisitor
{
   public:
	Saver(mrpt::config::CConfigFileBase& c, const std::string& section)
		: m_c(c), m_section(section)
	{
	}
	void real(const char*, double&, double, double, const char*) override;
	void integer(const char*, int&, int, int, const char*) override;
	void flag(const char*, bool&, const char*) override;
	void text(const char*, std::string&, const char*) override;
	void choice(
		const char*, std::string&, const std::vector<std::string>&,
		const char*) override;

   private:
	mrpt::config::CConfigFileBase& m_c;
	const std::string& m_section;
};

class KeyLister : public OptionsVisitor
{
   public:
	std::vector<std::string> keys;
	void real(const char* k, double&, double, double, const char*) override
	{
		keys.emplace_back(k);
	}
	void integer(const char* k, int&, int, int, const char*) override
	{
		keys.emplace_back(k);
	}
	void flag(const char* k, bool&, const char*) override
	{
		keys.emplace_back(k);
	}
	void text(const char* k, std::string&, const char*) override
	{
		keys.emplace_back(k);
	}
	void choice(
		const char* k, std::string&, const std::vector<std::string>&,
		const char*) override
	{
		keys.emplace_back(k);
	}
};
}  // namespace options_detail

/** Base of every options struct (CRTP). `Derived` provides
 * `static constexpr const char* kSection` (its INI section) and
 * `template <class V> void visitFields(V&)` (its field list).
 *
 * Loading is strict: every key of the section must be a field, every value
 * must parse and lie within its range; keys absent from the file keep their
 * in-class defaults. */
template <class Derived>
struct OptionsBase : public mrpt::config::CLoadableOptions
{
	void loadFromConfigFile(
		const mrpt::config::CConfigFileBase& c,
		const std::string& section) override
	{
		options_detail::rejectUnknownKeys(c, section, validKeys());
		// Load into a copy so a failure leaves *this untouched.
		Derived loaded = static_cast<const Derived&>(*this);
		options_detail::Loader loader(c, section);
		loaded.visitFields(loader);
		static_cast<Derived&>(*this) = loaded;
	}

	void saveToConfigFile(
		mrpt::config::CConfigFileBase& c,
		const std::string& section) const override
	{
		Derived copy = static_cast<const Derived&>(*this);
		options_detail::Saver saver(c, section);
		copy.visitFields(saver);
	}

	/** Loads from the struct's own section. */
	void load(const mrpt::config::CConfigFileBase& c)
	{
		loadFromConfigFile(c, Derived::kSection);
	}
	void save(mrpt::config::CConfigFileBase& c) const
	{
		saveToConfigFile(c, Derived::kSection);
	}

	std::vector<std::string> validKeys() const
	{
		Derived copy = static_cast<const Derived&>(*this);
		options_detail::KeyLister lister;
		copy.visitFields(lister);
		return lister.keys;
	}
};

}  // namespace placerec
