/* Multi-sensor place recognition (placerec). */
#pragma once

#include <string>

namespace placerec
{
/** Checks an INI file line by line before MRPT's reader sees it, because
 * that reader skips what it cannot parse: a section header without its
 * closing bracket (`[fabmap`) would leave its keys in no section and the
 * run on defaults without a word. Each line must be blank, a comment
 * (`#`, `;` or `//`), an MRPT directive (`@include`, `@define`), a
 * `[section]` header (a comment may follow) or `key = value` inside a
 * section; a key may appear once per section. Throws OptionsError naming
 * the file, the line and what is wrong. */
void checkIniSyntax(const std::string& path);

/** An INI line or value without the blanks around it (spaces, tabs, CR). */
std::string trimmed(const std::string& s);

}  // namespace placerec
