#!/usr/bin/env bash
# The runs behind docs/RESULTS.md's reproduction of the paper (Table 3, Fig. 3, Sec. 6.3).
#
#   bash benchmarks/paper_results.sh STAGE...      stages: pendulum pendulum-onpolicy invpend invpend10k
#                                                  invpend10k-keep reacher idp cheetah
#                                                  ablation-planner ablation-value export
#                                                  cheetah-full (the paper's scale, Ray)
#   AGENTS="mvc" bash benchmarks/paper_results.sh invpend     only these agents of a stage
#
# Each stage is one or more `mvc bench` commands writing under results/ (checkpoints included,
# not in git). A bench resumes: run a stage again after an interruption and only its unfinished
# phases run. `export` copies the result files (JSON, no checkpoints) to docs/data/ and redraws
# the tables (`mvc report`) and curves (`mvc plot`) there. Budgets are those of a shared 2-core
# CPU; the full-scale commands for a bigger machine are in docs/experiments/paper-benches.md.
set -euo pipefail
cd "$(dirname "$0")/.."
MVC=${MVC:-.venv/bin/mvc}
DATA=docs/data
BASELINES="sb3-contrib:TRPO sb3:PPO sb3:TD3 sb3:SAC sb3:DDPG"

agents() {  # --agent flags: $AGENTS if set (agents of a stage run apart, e.g. in two processes)
    local spec
    for spec in ${AGENTS:-$*}; do printf -- '--agent %s ' "$spec"; done
}

pendulum() {  # Table 3 and Fig. 3 on PendulumXi-v0: 6 agents x 3 seeds, Hard and Harder
    # shellcheck disable=SC2046
    "$MVC" bench --env PendulumXi-v0 $(agents mvc $BASELINES) \
        --agent-config "$DATA/table3_pendulum/agents.yaml" --seeds 3 --source-steps 8000 \
        --target-steps 3000 --eval-every 1000 --eval-episodes 5 --out results/table3_pendulum
}

pendulum_onpolicy() {  # TRPO and PPO with a source budget that lets them reach the others' score
    # shellcheck disable=SC2046
    "$MVC" bench --env PendulumXi-v0 $(agents sb3-contrib:TRPO sb3:PPO) \
        --agent-config "$DATA/table3_pendulum/agents.yaml" --seeds 3 --source-steps 100000 \
        --target-steps 3000 --eval-every 1000 --eval-episodes 5 --out results/pendulum_onpolicy
}

invpend() {  # Table 3 and Fig. 3 on InvertedPendulumXi-v0: 6 agents x 3 seeds, Harder
    # shellcheck disable=SC2046
    "$MVC" bench --env InvertedPendulumXi-v0 --variant harder $(agents mvc $BASELINES) \
        --agent-config "$DATA/table3_invpend/agents.yaml" --seeds 3 --source-steps 6000 \
        --target-steps 2000 --eval-every 1000 --eval-episodes 2 --out results/table3_invpend
}

invpend10k() {  # the same with the `invertedpendulum` preset at its budget: 10k source, Hard and Harder (Ray: 2 at once)
    # shellcheck disable=SC2046
    "$MVC" bench --env InvertedPendulumXi-v0 $(agents mvc $BASELINES) \
        --agent-config "$DATA/table3_invpend10k/agents.yaml" --seeds 3 --source-steps 10000 \
        --target-steps 2000 --eval-every 1000 --eval-episodes 10 --backend ray \
        --out results/table3_invpend10k
}

invpend10k_keep() {  # MVC of invpend10k fine-tuned on Hard with the source's replay buffer kept (one process)
    "$MVC" bench --env InvertedPendulumXi-v0 --variant hard --agent mvc \
        --agent-config "$DATA/table3_invpend10k/agents.yaml" --seeds 3 --source-steps 10000 \
        --target-steps 2000 --eval-every 1000 --eval-episodes 10 --keep-buffer \
        --out results/invpend10k_keep
}

reacher() {  # Table 3 and Fig. 3 on ReacherXi-v0 with the `reacher` preset: 10k source, Hard and Harder (Ray: 2 at once)
    # shellcheck disable=SC2046
    "$MVC" bench --env ReacherXi-v0 $(agents mvc $BASELINES) \
        --agent-config "$DATA/table3_reacher/agents.yaml" --seeds 3 --source-steps 10000 \
        --target-steps 2000 --eval-every 1000 --eval-episodes 10 --backend ray \
        --out results/table3_reacher
}

idp() {  # Table 3 and Fig. 3 on InvertedDoublePendulumXi-v0 with its preset: 30k source (TD3's plateau), Hard and Harder (Ray: 2 at once)
    # shellcheck disable=SC2046
    "$MVC" bench --env InvertedDoublePendulumXi-v0 $(agents mvc sb3:TD3 sb3:SAC sb3:PPO sb3-contrib:TRPO sb3:DDPG) \
        --agent-config "$DATA/table3_idp/agents.yaml" --seeds 3 --source-steps 30000 \
        --target-steps 2000 --eval-every 1000 --eval-episodes 10 --backend ray \
        --out results/table3_idp
}

cheetah() {  # the bigger task at a reduced budget: HalfCheetahXi-v0 -> Harder, 3 seeds (Ray: 2 at once)
    # shellcheck disable=SC2046
    "$MVC" bench --env HalfCheetahXi-v0 --variant harder $(agents mvc sb3:TD3) \
        --agent-config "$DATA/cheetah/agents.yaml" --seeds 3 --source-steps 20000 \
        --target-steps 5000 --eval-every 5000 --eval-episodes 5 --backend ray --out results/cheetah
}

cheetah_full() {  # the paper's scale, for a bigger machine: RAY_ADDRESS=auto joins a cluster
    # shellcheck disable=SC2046
    "$MVC" bench --env HalfCheetahXi-v0 $(agents mvc sb3:DDPG sb3-contrib:TRPO sb3:TD3 sb3:SAC) \
        --agent-config "$DATA/cheetah/agents_full.yaml" --seeds 3 --source-steps 1000000 \
        --target-steps 200000 --eval-every 10000 --eval-episodes 10 --backend ray \
        ${RAY_ADDRESS:+--ray-address "$RAY_ADDRESS"} --out results/cheetah_full
}

ablation_planner() {  # Sec. 6.3: planner starts x Adam steps, fine-tuning the pendulum sources
    for setting in "1000 0" "200 0" "200 4"; do
        read -r starts k <<<"$setting"
        local name="starts${starts}_k${k}" config
        config=$(mktemp --suffix .yaml)
        printf 'mvc: {preset: pendulum-short, planner_starts: %s, transfer_k: %s}\n' "$starts" "$k" >"$config"
        "$MVC" bench --env PendulumXi-v0 --variant harder --agent mvc --agent-config "$config" \
            --source-from results/table3_pendulum --seeds 3 --source-steps 0 --target-steps 3000 \
            --eval-every 1000 --eval-episodes 5 --out "results/ablation_planner/$name"
        rm -f "$config"
    done
}

ablation_value() {  # value TD on the current transition (paper Eq. 5) instead of replay batches
    "$MVC" bench --env PendulumXi-v0 --variant harder --agent mvc \
        --agent-config "$DATA/ablation_value/agents.yaml" --seeds 2 --source-steps 8000 \
        --target-steps 3000 --eval-every 1000 --eval-episodes 5 --out results/ablation_value
}

export_results() {  # results/<name> -> docs/data/<name>: JSON only, then tables and curves
    local name
    for dir in results/table3_pendulum results/pendulum_onpolicy results/table3_invpend results/table3_invpend10k results/invpend10k_keep results/table3_reacher results/table3_idp results/cheetah \
               results/ablation_planner/* results/ablation_value; do
        [ -n "$(find "$dir" -name results.json 2>/dev/null | head -1)" ] || continue  # no finished run
        name=${dir#results/}
        (cd "$dir" && find . -name '*.json' -print0) | while IFS= read -r -d '' file; do
            install -D -m 644 "$dir/$file" "$DATA/$name/$file"
        done
        "$MVC" report "$DATA/$name" >/dev/null
        "$MVC" plot "$DATA/$name" >/dev/null
        echo "exported $DATA/$name"
    done
}

STAGES="pendulum pendulum-onpolicy invpend invpend10k invpend10k-keep reacher idp cheetah cheetah-full ablation-planner ablation-value export"
[ $# -gt 0 ] || { sed -n 2,14p "$0"; exit 2; }
for stage in "$@"; do
    case " $STAGES " in
        *" $stage "*) ;;
        *) echo "unknown stage $stage; stages: $STAGES" >&2; exit 2 ;;
    esac
done
for stage in "$@"; do
    fn=${stage//-/_}
    [ "$fn" = export ] && fn=export_results
    "$fn"
done
