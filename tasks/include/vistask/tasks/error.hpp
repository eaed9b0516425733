#include <vistask/core/error.hpp>
