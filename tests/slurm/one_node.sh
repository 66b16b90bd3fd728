#!/usr/bin/env bash
# A one-node SLURM with accounting on this machine, for the slow SLURM test
# (tests/test_slurm.py) and for a user who wants to try a profile before their
# cluster: munge with its own key, MariaDB, slurmdbd, slurmctld and slurmd
# from Debian's packages, each a plain daemon (no init system), all state in
# one folder, on ports of their own; one partition (pqrep), one account (pqrep).
#
#   tests/slurm/one_node.sh start DIR   # installs the packages when missing (as root)
#   sbatch, squeue, sacct, snakemake --profile profiles/slurm ... then use it
#   tests/slurm/one_node.sh stop DIR    # stops what start started
#
# Runs as root (slurmd starts jobs as their user).  Ports: 16817-16819 and
# 13306.  slurm.conf and slurmdbd.conf go to /etc/slurm, where every Slurm
# command looks (Snakemake's job steps drop SLURM_CONF); a slurm.conf there
# that this script did not write stops it.
set -euo pipefail
ACTION=${1:?usage: one_node.sh start|stop DIR}
DIR=$(realpath -m "${2:?usage: one_node.sh start|stop DIR}")
PACKAGES="munge mariadb-server slurmdbd slurmctld slurmd slurm-client"
HOST=$(hostname -s)
CONF=/etc/slurm
MARK="# written by pqrep's tests/slurm/one_node.sh for $DIR"

log() { echo "one_node.sh: $*" >&2; }

wait_for() {  # wait_for SECONDS what command...
    local limit=$1 what=$2; shift 2
    for _ in $(seq $((limit * 5))); do "$@" >/dev/null 2>&1 && return 0; sleep 0.2; done
    log "$what did not come up in ${limit} s; its log: $DIR/log"; return 1
}

stop() {
    for pidfile in slurmd slurmctld slurmdbd mariadb munged; do
        pid=$(cat "$DIR/run/$pidfile.pid" 2>/dev/null) || continue
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        rm -f "$DIR/run/$pidfile.pid"
    done
    for f in slurm.conf slurmdbd.conf; do
        if head -1 "$CONF/$f" 2>/dev/null | grep -qF "$MARK"; then rm -f "$CONF/$f"; fi
    done
}

if [ "$ACTION" = stop ]; then stop; exit 0; fi
[ "$ACTION" = start ] || { log "unknown action $ACTION (start or stop)"; exit 2; }
[ "$(id -u)" = 0 ] || { log "must run as root"; exit 1; }

missing=$(for p in $PACKAGES; do dpkg -s "$p" >/dev/null 2>&1 || echo "$p"; done)
if [ -n "$missing" ]; then
    log "installing $missing"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing >/dev/null
fi

for f in slurm.conf slurmdbd.conf; do
    if [ -e "$CONF/$f" ] && ! head -1 "$CONF/$f" | grep -qF "$MARK"; then
        log "$CONF/$f exists and is not this script's: a SLURM is configured here already"; exit 1
    fi
done
mkdir -p "$DIR"/{run,log,state,spool,mysql} "$CONF"
CPUS=$(nproc)
MEMORY=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))  # MB, 1 GB left to the system

# munge, with its own key, on the default socket (Slurm's clients look there)
SOCKET=/run/munge/munge.socket.2
if munge -n >/dev/null 2>&1; then log "a munged already listens on $SOCKET: stop it first"; exit 1; fi
mkdir -p /run/munge
[ -f "$DIR/munge.key" ] || { dd if=/dev/urandom bs=1 count=1024 of="$DIR/munge.key" 2>/dev/null; chmod 400 "$DIR/munge.key"; }
munged --key-file="$DIR/munge.key" --socket="$SOCKET" --pid-file="$DIR/run/munged.pid" \
    --log-file="$DIR/log/munged.log" --seed-file="$DIR/run/munge.seed" --force
wait_for 10 munge munge -n

# MariaDB on 127.0.0.1:13306, a database user for slurmdbd
if [ ! -d "$DIR/mysql/mysql" ]; then
    mariadb-install-db --datadir="$DIR/mysql" --user=root --auth-root-authentication-method=socket >"$DIR/log/mariadb-install.log" 2>&1
fi
setsid mariadbd --datadir="$DIR/mysql" --user=root --socket="$DIR/run/mysql.sock" --port=13306 \
    --bind-address=127.0.0.1 --pid-file="$DIR/run/mariadb.pid" --log-error="$DIR/log/mariadb.log" \
    --innodb-buffer-pool-size=64M </dev/null >/dev/null 2>&1 &
wait_for 30 MariaDB mariadb --socket="$DIR/run/mysql.sock" -u root -e "select 1"
mariadb --socket="$DIR/run/mysql.sock" -u root -e "
    CREATE USER IF NOT EXISTS 'slurm'@'localhost' IDENTIFIED BY 'pqrep';
    CREATE USER IF NOT EXISTS 'slurm'@'127.0.0.1' IDENTIFIED BY 'pqrep';
    GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost';
    GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';"

cat >"$CONF/slurmdbd.conf" <<CONF
$MARK
AuthType=auth/munge
DbdHost=localhost
DbdPort=16819
SlurmUser=root
PidFile=$DIR/run/slurmdbd.pid
LogFile=$DIR/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=13306
StorageUser=slurm
StoragePass=pqrep
StorageLoc=slurm_acct_db
CONF
chmod 600 "$CONF/slurmdbd.conf"

cat >"$CONF/slurm.conf" <<CONF
$MARK
ClusterName=pqrep
SlurmctldHost=$HOST
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/linux
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStoragePort=16819
AccountingStorageEnforce=associations
JobCompType=jobcomp/none
InactiveLimit=0
KillWait=5
MinJobAge=300
SlurmctldTimeout=30
SlurmdTimeout=60
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEMORY State=UNKNOWN
PartitionName=pqrep Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF

slurmdbd
wait_for 30 slurmdbd sacctmgr -n list cluster
sacctmgr -i add cluster pqrep >/dev/null 2>&1 || true
sacctmgr -i add account pqrep Description=pqrep Organization=pqrep >/dev/null 2>&1 || true
sacctmgr -i add user root Account=pqrep DefaultAccount=pqrep >/dev/null 2>&1 || true

slurmctld
wait_for 30 slurmctld scontrol ping
slurmd
wait_for 60 "the node" bash -c "sinfo -h -o %t | grep -qx idle"
log "up: $CONF/slurm.conf, partition pqrep, account pqrep, $CPUS cores, $MEMORY MB"
