#include "geodata/geodata.hpp"
