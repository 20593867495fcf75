#include "core/CalibrationReader.h"
