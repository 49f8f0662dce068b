# Issue 15's showcase: System 1 free rocking (cases/system1_free_3pct.yaml:
# thesis Table 3-1, section 3.5.1) upright at rest under the 59 records of
# PEER set59 (the set OpenSeesMP's ground-motion example runs), each at 10
# scale factors, on the Winkler model and Housner's SRM side by side.
# The records are not bundled: link the folder of the set's .AT2 files as
# cases/sweeps/set59 (docs/sweep.md).  Each run lasts its record + 5 s.
case: ../system1_free_3pct.yaml
models: [winkler, srm]
records: ["set59/*.AT2"]
scales: 0.25:2.5:10
