// The 128x128 configurations of the chip, with 8-, 10- and 12-bit ADCs.
#include "hfgrid/rtl/chip.h"

namespace hfgrid::rtl {

template class Chip<128, 128, 8>;
template class Chip<128, 128, 10>;
template class Chip<128, 128, 12>;

}  // namespace hfgrid::rtl
