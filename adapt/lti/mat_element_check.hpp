#pragma once
// A look at a MAT v5 file's variables before libmatio lists them: Mat_VarReadNextInfo allocates
// and zeroes what the headers announce (a name's length, one pointer per cell or struct element),
// so a few lying header bytes cost gigabytes (found by fuzzing, tests/fuzz). A header element
// must fit in its variable, every element of a cell or struct is itself a data element of at
// least 8 bytes, and a numeric or char element takes a byte at least: a count that cannot fit
// in the bytes its array has is corrupt, at any depth of nesting.

#include <string>
#include <string_view>

#include "platform/core/result.hpp"

namespace midaas::lti {

// `element`: one top-level data element (tag included) of a v5 file, miMATRIX or miCOMPRESSED;
// `swap`: the file is big-endian. Errors start with `where`. Beyond the array headers and the
// element counts, the structure is left to libmatio, which reports what it cannot read.
Status check_element_counts(std::string_view element, bool swap, const std::string& where);

}  // namespace midaas::lti
