// Training and test data for the recognizer. The clip type itself lives in
// recognizer/labelled_clip.h because the recognizer consumes it and
// dependencies point down (datasets -> recognizer -> core).
#pragma once

#include "recognizer/labelled_clip.h"
