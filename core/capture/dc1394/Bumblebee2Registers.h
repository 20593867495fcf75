#pragma once

#include "core/capture/dc1394/Bumblebee2Camera.h"
#include "core/capture/dc1394/BumblebeeImage.h"
#include "core/capture/dc1394/Dc1394Bus.h"

#include <opencv2/core.hpp>

namespace stereoavoid {

// What the camera was set to send, and so how its frames are checked and decoded.
struct Bumblebee2Format {
    cv::Size size; // Format7 mode 3 at full size: each 16-bit pixel holds one byte of each camera
    Dc1394Coding coding = Dc1394Coding::Mono16;
    BayerPattern sensor = BayerPattern::Mono; // the sensor's filter, whichever coding was chosen
    bool leftFirst = false; // IMAGE_DATA_FORMAT read back big-endian: the left camera in each pixel's first byte
    BumblebeeDecodeOptions decode;
};

// Programs the open camera for streaming, trusting nothing the last program left in it: the
// coding from its Bayer tile register and options.coding, the 16-bit byte order (set, then read
// back: the order the camera reports decides which camera comes first), the default stereo pair, ISO 400, and Format7 mode 3 at its full size with
// the packet size that gives options.frameRate. Errors come without the "dc1394: GUID: " prefix.
Dc1394Result<Bumblebee2Format> configureBumblebee2(Dc1394Bus &bus, const Bumblebee2Options &options);

} // namespace stereoavoid
