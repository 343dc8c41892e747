"""The Python twin of tests/greedy_method.cc (keep them in step, line for line):
tasks by priority (highest first, then file order); for each, free robots by
squared distance to the task's place (then index) join while they fill a need,
each device filling one unit of one need; a task whose needs are all met gets
the coalition, scored with its value."""


def greedy(problem, params):
    del params  # no parameters
    tasks = problem["tasks"]
    robots = problem["robots"]
    order = sorted(range(len(tasks)), key=lambda t: -tasks[t]["priority"])  # stable
    used = [False] * len(robots)
    answer = []
    for t in order:
        task = tasks[t]
        candidates = []
        for r, robot in enumerate(robots):
            if robot["busy"] or used[r]:
                continue
            d2 = 0.0
            if task["place"] is not None and robot["pose"] is not None:
                dx = robot["pose"][0] - task["place"][0]
                dy = robot["pose"][1] - task["place"][1]
                d2 = dx * dx + dy * dy
            candidates.append((d2, r))
        candidates.sort()
        left = [need["count"] for need in task["needs"]]
        chosen, slots = [], {}
        for _, r in candidates:
            helps = False
            devices = robots[r]["devices"]
            device_used = [False] * len(devices)
            for i, need in enumerate(task["needs"]):
                for d, device in enumerate(devices):
                    if left[i] == 0:
                        break
                    if device_used[d] or device["kind"] != need["kind"]:
                        continue
                    if not all(device["attributes"].get(a, 0.0) >= m for a, m in need["min"].items()):
                        continue
                    device_used[d] = True
                    left[i] -= 1
                    helps = True
                    if need["slot"]:
                        slots[need["slot"]] = r
            if helps:
                chosen.append(r)
            if all(n == 0 for n in left):
                break
        if not chosen or not all(n == 0 for n in left):
            continue
        for r in chosen:
            used[r] = True
        answer.append({"task": t, "robots": sorted(chosen), "score": task["value"],
                       "score_name": "value", "slots": slots})
    return answer
