// The 100x100 configurations of the chip, with 8-, 10- and 12-bit ADCs.
#include "hfgrid/rtl/chip.h"

namespace hfgrid::rtl {

template class Chip<100, 100, 8>;
template class Chip<100, 100, 10>;
template class Chip<100, 100, 12>;

}  // namespace hfgrid::rtl
