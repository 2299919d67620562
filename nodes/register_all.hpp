// The one place every node family is registered (explicit, so the linker keeps them all).
#pragma once

#include "graph/registry.hpp"

namespace lintel {

void register_io(graph::Registry& registry);       // nodes/io/register.cpp
void register_cloud(graph::Registry& registry);    // nodes/cloud/register.cpp
void register_laser(graph::Registry& registry);    // nodes/laser/register.cpp
void register_doorway(graph::Registry& registry);  // nodes/doorway/register.cpp
void register_image(graph::Registry& registry);    // nodes/image/register.cpp
void register_stereo(graph::Registry& registry);   // nodes/stereo/register.cpp
void register_fusion(graph::Registry& registry);   // nodes/fusion/register.cpp
void register_detect(graph::Registry& registry);   // nodes/detect/register.cpp

// Every family, plus the framework's probe nodes.
void register_all(graph::Registry& registry);

// A registry of every family and the probe nodes, built on first use and shared (it is only
// read once built), for programs that need no other: tests and benchmarks.
const graph::Registry& all_nodes();

}  // namespace lintel
