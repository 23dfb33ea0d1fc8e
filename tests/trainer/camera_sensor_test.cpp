// Sensors with their own clock, and the camera sensors end to end.
#include "trainer/camera_sensor.hpp"

#include <catch2/catch.hpp>
