% Hand-over, the jobs (R12): with hand_over, the part that a take picks up may pass
% from the carrying arm to another before its put. A hand-over is two jobs at
% one place and tick: hand(S2,P) of the giving arm, the primitive, and
% recv(S2,P) of the taking arm, its companion, which keeps that arm busy and
% there. The solver hands over at the take's place or the put's place. In
% first-choice mode only a part's first arm is allowed (resources.lp), so no arm
% may take it (handover.lp).
%
% Reads:
%   hand_over, carry(S1,S2), place_of(J,P), kind_duration(hand_over,D), init_carries(A,X),
%   resume(X,B), step(S), init_at(A,P)
% Defines:
%   hand_place(S2,P)   the part that step S2 sets down may be handed over at place P
%   companion(J)       job J is the taking arm's half of a hand-over, no primitive of its own
%   dur(J,D), place_of(J,P) of the jobs hand(S2,P) and recv(S2,P)

% Define
hand_place(S2,P) :- hand_over, carry(S1,S2), place_of(S1,P).
hand_place(S2,P) :- hand_over, carry(S1,S2), place_of(S2,P).
% a part in an arm's hand at a mid-work start: where the arm is, or at the put
hand_place(act(X,B),P) :- hand_over, init_carries(A,X), resume(X,B), step(act(X,B)), init_at(A,P).
hand_place(act(X,B),P) :- hand_over, init_carries(A,X), resume(X,B), place_of(act(X,B),P).
hand_ticks(D) :- kind_duration(hand_over,D).
hand_ticks(1) :- hand_over, not kind_duration(hand_over,_).
dur(hand(S2,P),D) :- hand_place(S2,P), hand_ticks(D).
dur(recv(S2,P),D) :- hand_place(S2,P), hand_ticks(D).
place_of(hand(S2,P),P) :- hand_place(S2,P).
place_of(recv(S2,P),P) :- hand_place(S2,P).
companion(recv(S2,P)) :- hand_place(S2,P).
