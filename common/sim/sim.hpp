#pragma once
// All simulated devices of the project in one include: scenario scripts, operator, haptic
// arm, OMAV plant, contact world and F/T sensor (namespace teleop::sim).

#include "sim/contact.hpp"
#include "sim/ft_sensor.hpp"
#include "sim/haptic_arm.hpp"
#include "sim/omav.hpp"
#include "sim/operator.hpp"
#include "sim/scenario.hpp"
