// The error types' key functions: one type_info per error for the whole program, whichever shared object throws
// or catches (the command modules are loaded with dlopen).
#include "ris/core/error.h"

namespace ris {

InputError::~InputError() = default;
UnknownWordError::~UnknownWordError() = default;
StoreError::~StoreError() = default;
EnvironmentError::~EnvironmentError() = default;

}  // namespace ris
