#pragma once
/// @file
/// Umbrella header of the serve component, qaview::serve (find_package(qaview COMPONENTS serve)):
/// the web server over a session (tests/core checks that it lists every header of the component).

#include "qaview/serve/api.hpp"
#include "qaview/serve/question_queue.hpp"
#include "qaview/serve/question_store.hpp"
#include "qaview/serve/server.hpp"
