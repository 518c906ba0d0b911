#pragma once
/// @file
/// Umbrella header: everything public in qaview.

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/progress.hpp"
#include "qaview/render/image.hpp"
#include "qaview/world/camera.hpp"
#include "qaview/world/geometry.hpp"
#include "qaview/world/information_field.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/prior.hpp"
#include "qaview/world/rasterize.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"
#include "qaview/world/world.hpp"
#include "qaview/topology/topological_map.hpp"
#include "qaview/language/corpus.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/language/similarity.hpp"
#include "qaview/language/text.hpp"
