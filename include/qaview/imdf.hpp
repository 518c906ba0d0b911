#pragma once
/// @file
/// Umbrella header of the imdf component, qaview::imdf (find_package(qaview COMPONENTS imdf)):
/// IMDF import (tests/core checks that it lists every header of the component).

#include "qaview/world/imdf.hpp"
