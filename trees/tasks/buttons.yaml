# Press a push button of the board: the start (blue) or stop (red) button.
# Runnable alone: `rgc run trees/tasks/buttons.yaml` locates the board and presses blue.
include: [localize.yaml]
main: press_blue_alone
trees:
  press_button:
    # force: the press, N (null: press_button's force in configs/pcac.yaml)
    params: {button: button_blue, force: null}
    root:
      sequence:
        name: press ${button}
        children:
          - GripperMove: {params: {width: 0.0, speed: 0.1}}
          # the closed fingers press a round cap the same way half turned: that way where the
          # nominal one cannot reach down to the cap (the elbow at its limit, the board near
          # the base)
          - MoveToTaskPose: {params: {task: "${button}", height: 0.05, approach: 0.048,
                                      symmetric: true, symmetric_policy: fallback}}
          # down to 2 mm above the cap: the line ends in free space (the board's height is
          # known by touch), so its integral may take out the few mm that the arm's friction
          # leaves sideways (a press 2.6 mm off the cap's centre lands a pad on the bezel, the
          # switch short of closing); the press goes on until it feels the cap
          # the last 1.5 cm at 0.1 m/s, as the whole line was (0.85 s; now 0.5 s)
          - MoveLinear: {params: {axis: z, frame: board, distance: -0.05, speed: 0.3,
                                  acceleration: 3.0, final_distance: 0.015, final_speed: 0.1,
                                  tolerance: 0.005}}
          - PressButton: {params: {force: "${force}", hold_s: 0.3, reached: 0.8}}
          - MoveLinear: {name: retreat, params: {axis: z, frame: board, distance: 0.05,
                                                 speed: 0.25, acceleration: 2.0, settle: false}}
  press_blue_alone:
    root:
      sequence:
        children:
          - subtree: {tree: localize}
          - subtree: {tree: press_button, params: {button: button_blue}}
