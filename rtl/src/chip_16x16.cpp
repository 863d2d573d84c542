// The 16x16 configurations of the chip, with 8-, 10- and 12-bit ADCs.
#include "hfgrid/rtl/chip.h"

namespace hfgrid::rtl {

template class Chip<16, 16, 8>;
template class Chip<16, 16, 10>;
template class Chip<16, 16, 12>;

}  // namespace hfgrid::rtl
