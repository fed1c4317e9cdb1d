// Spectrum files: Hydra's .spd and CSV tables, into hydra_core/spectra/spectrum.h's
// TabulatedSpectrum.
#pragma once
#include <string>

#include "hydra_core/spectra/spectrum.h"

namespace hf {

// Readers. Both fail with "file:line: ..." on malformed input (non-numbers, NaN/Inf, unsorted or
// duplicate wavelengths, empty file).
// .spd: "lambda value" per line, '#' comments.
TabulatedSpectrum loadSpd(const std::string& path);
// CSV with a header row; column by name ("" = first value column).
TabulatedSpectrum loadCsvSpectrum(const std::string& path, const std::string& column = "");
// The same parsers on a file's bytes (`path` names it in messages).
TabulatedSpectrum parseSpd(const std::string& text, const std::string& path);
TabulatedSpectrum parseCsvSpectrum(const std::string& text, const std::string& path, const std::string& column = "");
// Either, by extension; "file.csv:column" selects a column.
TabulatedSpectrum loadSpectrumFile(const std::string& pathAndColumn);

}  // namespace hf
