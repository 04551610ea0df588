string<=32 rig
int64 stamp_ns
string source
string yaml
