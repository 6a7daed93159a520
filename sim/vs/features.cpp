#include "sim/vs/features.hpp"
