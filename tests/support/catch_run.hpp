#pragma once
// Runs Catch2's session (implemented once, in catch_impl.cpp) for the tests' mains.
namespace qaview::test {
int run_catch(int argc, char** argv);
}  // namespace qaview::test
