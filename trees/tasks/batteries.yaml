# The batteries: unlatch and open the lid, take each AA cell out of the cradle and insert it
# in a storage hole (Algorithm 1 around a PCAC insertion), let go.
# Runnable alone: `rgc run trees/tasks/batteries.yaml` locates the board and starts the trial.
include: [buttons.yaml, localize.yaml]
main: batteries_alone
trees:
  open_lid:
    root:
      sequence:
        name: open lid
        children:
          - GripperMove: {name: open fingers, params: {width: 0.03, speed: 0.1}}
          - MoveToTaskPose:
              name: over tab
              params: {task: battery_lid, height: 0.05, nearest: home, symmetric: true,
                       symmetric_policy: fallback}
          # the fingertips end on the lid around the tab. The last 1.5 cm at 0.1 m/s, as the
          # whole line was (0.85 s; now 0.5 s). With the hold's integral (it pushes the pads
          # on the lid with at most motion.yaml's 10 N): without it, the joints' friction held
          # seed 9607's hand still 3.9 mm and 1.7 deg short, touching nothing, and the line
          # failed; on the ideal cell's seeds 5000-5049 the lid's skills all succeeded and left
          # it shut four times (on 5012 the tab slipped from the fingers in the lift): cell 1's
          # pick then stopped on its plate, 28-43 mm short. With it, 48/48 of 9600-9647 (46
          # without), 45/50 of ideal 5000-5049 (41), the tuning range's 23/24 as before
          - MoveLinear: {name: down to tab, params: {axis: z, frame: board, distance: -0.05,
                                                    speed: 0.3, acceleration: 3.0,
                                                    final_distance: 0.015, final_speed: 0.1}}
          - Grasp: {name: grasp tab, params: {width: 0.020, force: 10.0, eps: 0.002}}
          # the latch: push the tab 4 mm towards the hinge, then turn the lid about it. At
          # 1 cm/s reached in 0.05 s: the default ramp (4 x speed per second, 0.25 s each way)
          # made the 4 mm take 0.75 s
          - MoveLinear: {name: unlatch, params: {axis: y, frame: board, distance: 0.004,
                                                 speed: 0.01, acceleration: 0.2}}
          # past vertical, where gravity keeps the lid open. The pinch across the tab's ends
          # is a pivot parallel to the hinge: the hand keeps looking down and the tab turns
          # between the fingers. At 0.12 m/s (1.2 s, 0.4 s less) seed 3's (ideal) motion over
          # cell 1 was then held up 14 mm short, the lid not where the planner had it (not
          # diagnosed): 0.08 m/s. Holding: a tab that slipped from the fingers (ideal seed
          # 5012, before the line down kept its integral) had let every skill of the lid
          # succeed with the lid shut.
          - MoveArc:
              name: lift lid
              params: {pivot: [0.040, 0.0, 0.0255], axis: [-1.0, 0.0, 0.0], angle_deg: 108.0,
                       turn_hand: false, tolerance: 0.01, speed: 0.08, holding: true}
          # 10 mm clear of the tab's ends (20 mm between the fingers) on either side: enough to
          # back off straight up (fully open, 0.08 m, took 0.6 s)
          - GripperMove: {name: release tab, params: {width: 0.04, speed: 0.1}}
          - MoveLinear: {name: back off, params: {axis: z, frame: board, distance: 0.08,
                                                  tolerance: 0.01, speed: 0.25, acceleration: 2.0,
                                                  settle: false}}
          # the lid now stands up behind the cells: the planner keeps out of it
          - UpdateWorld: {name: lid is open, params: {add: [lid_open], remove: [lid_tab]}}
  cell:
    # the grip on a cell is symmetric; the nominal way keeps the hand's camera off the open
    # lid behind the cells, the half-turned one is taken only when the nominal is out of reach
    # turns: further ways to turn the grip (deg about the tool), tried after the nominal one;
    # pick: the tree that picks it (taskboard_fast.yaml's opens the fingers on the way);
    # retreat: how far the hand backs off once it has let go, m
    params: {cell: battery_1, hole: storage_1, turns: [], pick: pick_cell, retreat: 0.06}
    root:
      sequence:
        name: ${cell} to ${hole}
        children:
          # a failed pick backs off, finds the board again by touch and picks once more
          - selector:
              name: pick ${cell}
              children:
                - subtree: {tree: "${pick}", name: pick, params: {cell: "${cell}", turns: "${turns}"}}
                - sequence:
                    name: pick again
                    children:
                      - subtree: {tree: relocalize}
                      - subtree: {tree: "${pick}", name: pick, params: {cell: "${cell}", turns: "${turns}"}}
          # the planner keeps the held cell (50.5 mm, 42.5 mm below the pads' centre) out of
          # the board: unattached, a planned pre-insertion dragged seed 0's across the battery
          # box and out of the fingers
          - UpdateWorld: {name: cell in hand, params: {add: [cell_in_hand]}}
          - selector:
              name: insert ${cell}
              children:
                - subtree: {tree: insert_cell, name: insert, params: {hole: "${hole}"}}
                - sequence:
                    name: insert again
                    children:
                      - subtree: {tree: back_off}
                      - subtree: {tree: insert_cell, name: insert, params: {hole: "${hole}"}}
          # the fingers centre the cell along their closing axis (the task's y)
          - ObserveFeature: {name: hole seen, params: {task: "${hole}", axes: [y], sigma: 0.0005}}
          - GripperMove: {name: release, params: {width: 0.03, speed: 0.1}}
          - UpdateWorld: {name: cell stored, params: {add: ["cell_in_${hole}"], remove: [cell_in_hand]}}
          - MoveLinear: {name: retreat, params: {axis: z, frame: board, distance: "${retreat}",
                                                 speed: 0.25, acceleration: 2.0, settle: false}}
  pick_cell:
    params: {cell: battery_1, turns: []}
    root:
      sequence:
        name: pick ${cell}
        children:
          # open just enough for the 14.5 mm cell: the pads stay clear of its neighbour
          - GripperMove: {name: open, params: {width: 0.024, speed: 0.1}}
          - MoveToTaskPose:
              name: over cell
              params: {task: "${cell}", height: 0.08, turns_deg: "${turns}", symmetric: true,
                       symmetric_policy: fallback}
          # the last 2 cm, where the pads pass the cell's top, at 0.12 m/s as the whole line
          # was (0.88 s; now 0.58 s)
          - MoveLinear: {name: down to cell, params: {axis: z, frame: board, distance: -0.08,
                                                      speed: 0.3, acceleration: 3.0,
                                                      final_distance: 0.02, final_speed: 0.12}}
          - Grasp: {name: grasp cell, params: {width: 0.0145, force: 30.0, eps: 0.002}}
          - PullOut: {name: pull cell, params: {distance: 0.03, force: 10.0}}
          - MoveLinear: {name: lift cell, params: {axis: z, frame: board, distance: 0.03,
                                                   speed: 0.2, acceleration: 1.5}}
  insert_cell:
    params: {hole: storage_1}
    root:
      retry_adapt:
        name: insert cell (Algorithm 1)
        # the fingers centre a cell along their closing axis only: search the plane
        ports: {offset: "{cell_offset}"}
        params: {n_max: 8, delta: 0.0004, pattern: spiral}
        child: &insert_cell_attempt
          sequence:
            name: attempt
            children:
              # planned: the half-turned grip swings the hand across the open lid's top edge
              # on a straight joint-space segment (and knocks the lid shut). 13 mm higher than
              # the insertion's start: there the held cell clears the housing's 10 mm padding
              # (motion.yaml planner.obstacle_padding), which refuses the start itself
              - MoveToTaskPose:
                  name: over hole
                  ports: {offset: "{cell_offset}"}
                  params: {task: "${hole}", height: 0.045, symmetric: true}
              # on the default ramp (0.25 s each way): reached in 0.05 s (acceleration 1.0, 0.22
              # s less), seed 9322's cell 2 landed on the hole's rim and never rested, in both
              # trees (tuning seeds)
              - MoveLinear: {name: pre-insertion, params: {axis: z, frame: board,
                                                          distance: -0.013, speed: 0.05}}
              # a light spiral on the hole's rim until the cell drops in (a cell shifts in
              # the grip: a wider search); the cell's end meets the rim 5.8-9.5 mm below the
              # start (a rest shallower than 2 mm is the cell in the air). A cell that slides
              # straight in never rests on the rim, and under the search's 3 N it stalled in
              # the hole's friction short of z_lim (seed 9322's cell 2 at 24.4 of 26 mm, tuning
              # seeds): 12 mm deep, past the deepest rim (9.5 mm) and the drop (1.5 mm), it is
              # in and the task's 8 N pushes it home
              - Insert:
                  name: insert
                  params: {pcac: insert_battery, z_lim: 0.026, t_lim: 3.0, search: spiral,
                           search_force: 3.0, search_pitch: 0.0015, search_speed: 0.005,
                           drop: 0.0015, search_radius_max: 0.005, rest_from: 0.002,
                           in_from: 0.012, timeout_s: 14.0}
  # one attempt of the same insertion, without Algorithm 1 around it (the app baseline,
  # trees/app.yaml): the attempt above, shared by the YAML anchor
  insert_cell_once:
    params: {hole: storage_1}
    root: *insert_cell_attempt
  batteries:
    # pick, retreat: as the cell's
    params: {pick: pick_cell, retreat: 0.06}
    root:
      sequence:
        name: batteries
        children:
          - subtree: {tree: open_lid}
          - subtree:
              tree: cell
              name: cell 1
              params: {cell: battery_1, hole: storage_1, pick: "${pick}", retreat: "${retreat}"}
          - subtree:
              tree: cell
              name: cell 2
              # a diagonal grip before the half turn, whose camera would meet the open lid
              params: {cell: battery_2, hole: storage_2, turns: [-40.0, 40.0], pick: "${pick}",
                       retreat: "${retreat}"}
  batteries_alone:
    root:
      sequence:
        children:
          - subtree: {tree: localize}
          - subtree: {tree: press_button, params: {button: button_blue}}
          - subtree: {tree: batteries}
