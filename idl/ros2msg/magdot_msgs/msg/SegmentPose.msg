string<=32 segment
float64[3] position_mm
float64[4] orientation_wxyz
