package robozoo;

import robocode.CustomEvent;
import robocode.SkippedTurnEvent;
import robocode.robotinterfaces.IAdvancedEvents;
import robocode.robotinterfaces.IAdvancedRobot;

/**
 * A robozoo bot playing inside real Robocode as an AdvancedRobot (wall damage, no fire assist,
 * SkippedTurnEvents), for robozoo bots with advanced = True. Robocode gives it an advanced peer;
 * the handlers and the turn loop are RobozooBasicBridge's.
 */
public class RobozooBridge extends RobozooBasicBridge implements IAdvancedRobot, IAdvancedEvents {
    public IAdvancedEvents getAdvancedEventListener() { return this; }
    public void onSkippedTurn(SkippedTurnEvent e) { link.event(e); }
    public void onCustomEvent(CustomEvent e) { }
}
