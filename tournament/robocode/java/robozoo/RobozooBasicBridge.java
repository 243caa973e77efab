package robozoo;

import robocode.*;

/**
 * A robozoo bot playing inside real Robocode as a basic Robot (no wall damage, the engine's fire
 * assist), for robozoo bots with advanced = False (the shipped dqn). Every turn goes through Link.
 */
public class RobozooBasicBridge extends Robot {
    final Link link = new Link(this, this instanceof robocode.robotinterfaces.IAdvancedRobot);

    public void run() { link.run(); }

    public void onScannedRobot(ScannedRobotEvent e) { link.scanned(e); }
    public void onHitByBullet(HitByBulletEvent e) { link.event(e); }
    public void onHitWall(HitWallEvent e) { link.event(e); }
    public void onHitRobot(HitRobotEvent e) { link.event(e); }
    public void onBulletHit(BulletHitEvent e) { link.event(e); }
    public void onBulletHitBullet(BulletHitBulletEvent e) { link.event(e); }
    public void onBulletMissed(BulletMissedEvent e) { link.event(e); }
    public void onRobotDeath(RobotDeathEvent e) { link.event(e); }
    public void onWin(WinEvent e) { link.event(e); }
    public void onDeath(DeathEvent e) { link.died(e); }
    public void onRoundEnded(RoundEndedEvent e) { link.roundEnded(e); }
    public void onBattleEnded(BattleEndedEvent e) { link.battleEnded(); }
}
