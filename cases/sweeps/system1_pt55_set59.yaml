# Issue 15's showcase: System 1 with 5.5 kip of prestress (cases/system1_cr_5p5kip_3pct.yaml:
# thesis Table 4-1 and 4.5.2) upright at rest under the 59 records of
# PEER set59 (the set OpenSeesMP's ground-motion example runs), each at 10
# scale factors, on the Winkler model and the SRM-CR (controlled rocking) side by side.
# The records are not bundled: link the folder of the set's .AT2 files as
# cases/sweeps/set59 (docs/sweep.md).  Each run lasts its record + 5 s.
case: ../system1_cr_5p5kip_3pct.yaml
models: [winkler, srm-cr]
records: ["set59/*.AT2"]
scales: 0.25:2.5:10
