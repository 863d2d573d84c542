// The chip-level scenarios (one per block or property); see scenarios() in tb_scenarios.cpp.
#pragma once

#include "tb_context.h"

namespace hfgrid::tb {

void scenario_protocol(TbContext& ctx);
void scenario_reset(TbContext& ctx);
void scenario_irq(TbContext& ctx);
void scenario_bad_input(TbContext& ctx);
void scenario_cells(TbContext& ctx);
void scenario_autoinc(TbContext& ctx);
void scenario_shadow(TbContext& ctx);
void scenario_adc(TbContext& ctx);
void scenario_burst(TbContext& ctx);
void scenario_packed(TbContext& ctx);
void scenario_descent(TbContext& ctx);
void scenario_speed(TbContext& ctx);

}  // namespace hfgrid::tb
