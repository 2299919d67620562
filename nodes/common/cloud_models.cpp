// Port-type tags of the cloud models (one translation unit, see graph/types.hpp).
#include "nodes/common/cloud_models.hpp"

LINTEL_DEFINE_PORT_TYPE(lintel::Planes, "Planes", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Lines, "Lines", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Clusters, "Clusters", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Polygon, "Polygon", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::OrientedBoxes, "OrientedBoxes", nullptr)
