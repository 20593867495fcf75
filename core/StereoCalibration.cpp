#include "core/StereoCalibration.h"
