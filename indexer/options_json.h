// The options JSON visitors (core/options_json.h), under the name indexer/
// and cli/ include.
#pragma once

#include "core/options_json.h"
