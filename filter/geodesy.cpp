#include "filter/geodesy.hpp"
