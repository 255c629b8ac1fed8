# Provides meta-information about a visual pipeline.
Header header
string method
string database_location
int32 database_version
