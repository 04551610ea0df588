string<=32 body
int64 stamp_ns
uint64 seq
SegmentPose[<=64] segments
JointAngles[<=64] joints
uint64 session
