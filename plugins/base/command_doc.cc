#include "plugins/base/command_doc.h"

#include <stdexcept>

namespace gymsim {

const std::string& CommandDoc::operator[](const std::string& argument) const {
  for (const ArgumentDoc& a : arguments) {
    if (a.name == argument) return a.doc;
  }
  throw std::logic_error(name + " has no argument '" + argument + "'");
}

}  // namespace gymsim
