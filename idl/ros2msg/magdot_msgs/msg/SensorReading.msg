uint16 sensor
float32 bx_ut
float32 by_ut
float32 bz_ut
float32 temp_c
bool clipped
float32 sigma_ut
uint8 clipped_axes
