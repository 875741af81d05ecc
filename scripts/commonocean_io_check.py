"""Runs in scripts/test_commonocean.sh's throwaway venv, where commonocean-io (which pins numpy 1.24) is
installed and colregs_gym is not: ``read FILE...`` prints what CommonOcean's own reader makes of each
file as JSON; ``write FILE`` writes a scenario with CommonOcean's own writer."""

import json
import sys

import numpy as np


def read(paths):
    from commonocean.common.file_reader import CommonOceanFileReader

    out = {}
    for path in paths:
        scenario, problems = CommonOceanFileReader(path).open()
        (pp,) = problems.planning_problem_dict.values()
        obstacles = []
        for ob in sorted(scenario.dynamic_obstacles, key=lambda o: o.obstacle_id):
            states = ob.prediction.trajectory.state_list
            obstacles.append({
                "initial": [*map(float, ob.initial_state.position), float(ob.initial_state.orientation),
                            float(ob.initial_state.velocity)],
                "length": float(ob.obstacle_shape.length), "width": float(ob.obstacle_shape.width),
                "first_step": int(states[0].time_step), "last_step": int(states[-1].time_step),
                "last": [*map(float, states[-1].position), float(states[-1].orientation)],
            })
        goal = pp.goal.state_list[0]
        out[path] = {"dt": float(scenario.dt), "obstacles": obstacles,
                     "own": [*map(float, pp.initial_state.position), float(pp.initial_state.orientation),
                             float(pp.initial_state.velocity)],
                     "goal": [*map(float, goal.position.center), float(goal.position.radius)],
                     "goal_end": int(goal.time_step.end)}
    print(json.dumps(out))


def write(path):
    from commonocean.common.file_writer import CommonOceanFileWriter, OverwriteExistingFile
    from commonocean.planning.goal import GoalRegion
    from commonocean.planning.planning_problem import PlanningProblem, PlanningProblemSet
    from commonocean.prediction.prediction import TrajectoryPrediction
    from commonocean.scenario.obstacle import DynamicObstacle, ObstacleType
    from commonocean.scenario.scenario import Scenario, ScenarioID, Tag
    from commonocean.scenario.state import InitialState, YPState
    from commonocean.scenario.trajectory import Trajectory
    from commonroad.common.util import Interval
    from commonroad.geometry.shape import Circle, Rectangle
    from commonroad.scenario.state import CustomState

    # A target heading west (orientation pi) at 5 m/s from 1000 m north, 600 m east, for 200 steps of
    # 0.5 s; the own ship heading north (orientation pi/2) at 4 m/s towards a goal 1500 m north.
    sc = Scenario(0.5, ScenarioID(map_name="Crossing", map_id=1))
    init = InitialState(position=np.array([600.0, 1000.0]), orientation=np.pi, velocity=5.0, velocity_y=0.0,
                        time_step=0, yaw_rate=0.0)
    states = [YPState(position=np.array([600.0 - 2.5 * k, 1000.0]), orientation=np.pi, velocity=5.0, time_step=k)
              for k in range(1, 201)]
    shape = Rectangle(20.0, 5.0)
    sc.add_objects(DynamicObstacle(sc.generate_object_id(), ObstacleType.MOTORVESSEL, shape, init,
                                   TrajectoryPrediction(Trajectory(1, states), shape)))
    goal = GoalRegion([CustomState(position=Circle(30.0, np.array([0.0, 1500.0])), time_step=Interval(0, 200))])
    own = InitialState(position=np.array([0.0, 0.0]), orientation=np.pi / 2, velocity=4.0, velocity_y=0.0,
                       time_step=0, yaw_rate=0.0)
    problem = PlanningProblem(sc.generate_object_id(), own, goal)
    CommonOceanFileWriter(sc, PlanningProblemSet([problem]), "test", "test", "test",
                          tags={Tag.OPENSEA}).write_to_file(path, OverwriteExistingFile.ALWAYS)


if __name__ == "__main__":
    {"read": lambda: read(sys.argv[2:]), "write": lambda: write(sys.argv[2])}[sys.argv[1]]()
