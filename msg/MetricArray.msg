Header header
int32 model_version          # ledger entry the metrics belong to
soilbin_twin/Metric[] metrics
