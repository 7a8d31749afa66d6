// Private alias of the public suggestion header for the parser's sources.
#pragma once
#include "weave/lang/suggest.hpp"
