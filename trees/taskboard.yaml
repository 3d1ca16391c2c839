# The whole Robothon 2021 task board, as the paper's Task Scheduler runs it (Section III-B):
# locate the board, then each task in turn; the judge's trial runs from the blue button to the
# red one. Each task is a subtree of its own file under tasks/, runnable alone.
include: [tasks/buttons.yaml, tasks/key.yaml, tasks/plug.yaml, tasks/batteries.yaml]
main: taskboard
trees:
  taskboard:
    root:
      sequence:
        name: taskboard
        children:
          - LocateBoard: {name: locate board}
          - subtree: {tree: press_button, name: start, params: {button: button_blue}}
          - subtree: {tree: key}
          - subtree: {tree: plug}
          - subtree: {tree: batteries}
          - subtree: {tree: press_button, name: stop, params: {button: button_red}}
          - MoveHome: {name: home}
