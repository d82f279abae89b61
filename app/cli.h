#pragma once
// racsim command line: parses options, calls the library, prints.
// Exit status: 0 ok (completed, or diverged and meeting its expectations),
// 1 other failure, 2 bad input (scenario or options), 3 failed expectation.

namespace racsim::app {

int main_cli(int argc, char** argv);

}  // namespace racsim::app
