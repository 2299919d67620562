#include "nodes/common/image_types.hpp"

LINTEL_DEFINE_PORT_TYPE(lintel::Image, "Image", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Camera, "Camera", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::StereoCamera, "StereoCamera", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Segments2D, "Segments2D", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::DoorCandidates2D, "DoorCandidates2D", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Disparity, "Disparity", nullptr)
