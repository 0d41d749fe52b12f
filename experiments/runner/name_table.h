#pragma once
// The runner's name tables are base's (base/name_table.h): one {name, value} table per enum,
// kept next to the enum (sim's, learn's or a kind's own), used by settings, validation and
// output alike.

#include "base/name_table.h"

namespace ltldmp::experiments::runner {

using base::FindNamed;
using base::Named;
using base::NamesOf;
using base::OneOfNames;

}  // namespace ltldmp::experiments::runner
