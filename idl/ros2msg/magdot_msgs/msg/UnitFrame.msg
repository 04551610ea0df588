string<=32 unit
uint64 seq
int64 stamp_ns
SensorReading[<=32] readings
uint64 session
