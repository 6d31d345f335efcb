"""The paper's state8 week over rosbridge with the real ROS client, roslibpy.

Usage: python roslibpy_state8.py HOST PORT TOKEN EVENTS_FILE
Prints "ok" when the hint and the explanation are the paper's; exits non-zero otherwise.
"""

import json
import sys
import threading

import roslibpy

HINT = "Try removing a Levodopa from Wednesday."


def main():
    host, port, token, events_file = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
    ros = roslibpy.Ros(host=host, port=port, headers={"Authorization": "Bearer " + token})
    ros.run(timeout=60)
    try:
        opened = roslibpy.Service(ros, "/candor/ann/open", "candor/Open").call(
            roslibpy.ServiceRequest({"case": "state8"}), timeout=120
        )
        assert opened["session"], opened

        actions = []
        hinted = threading.Event()

        def on_action(message):
            action = json.loads(message["data"])
            actions.append(action)
            if action.get("action") == "say" and action.get("level"):
                hinted.set()

        roslibpy.Topic(ros, "/candor/ann/actions", "std_msgs/String").subscribe(on_action)
        events = roslibpy.Topic(ros, "/candor/ann/events", "std_msgs/String")
        events.advertise()
        with open(events_file) as lines:
            first = lines.readline().strip()
        events.publish(roslibpy.Message({"data": first}))
        assert hinted.wait(120), "no hint came back: %r" % actions
        said = [a.get("text") for a in actions if a.get("action") == "say"]
        assert HINT in said, said

        why = roslibpy.Service(ros, "/candor/ann/explain", "candor/Explain").call(
            roslibpy.ServiceRequest({"t": 47.0}), timeout=120
        )
        sources = {source for _, source in why["trace"]}
        for wanted in ("Given", "ConceptNet", "Given preference", "calendar", "Rule fired"):
            assert wanted in sources, (wanted, sorted(sources))
        assert "Levodopa" in why["text"], why["text"]
        print("hint:", HINT)
        print("explanation:", why["text"])
        print("ok")
    finally:
        ros.terminate()


if __name__ == "__main__":
    main()
