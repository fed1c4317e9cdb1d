// Numbers and booleans written as text: the one parser of every value a scene, a settings file or
// the command line gives (the scene builder, scene_io/builder/numbers.cpp, and ParamSet,
// params.h). Each reports what is wrong; the caller words the located message.
#pragma once
#include <string>

namespace hf {

enum class NumberText { Ok, NotANumber, NonFinite, OutOfRange };

// The whole of `text` (leading and trailing blanks allowed) as one number in strtod's syntax,
// rounded once to float; a value beyond the float range is OutOfRange, tiny values underflow.
NumberText parseFloatText(const std::string& text, float& out);
// The whole of `text` (blanks allowed) as a base-10 int, or an integral float such as "2.0" or
// "1e3" (as some exporters write integers).
NumberText parseIntText(const std::string& text, long& out);
// true/false, 1/0, on/off, yes/no; false when `text` is none of them.
bool parseBoolText(const std::string& text, bool& out);

}  // namespace hf
