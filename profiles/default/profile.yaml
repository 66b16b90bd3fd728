# Local runs (picked up automatically: this is the workflow's default profile).
cores: all
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
keep-going: false
